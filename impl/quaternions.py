"""Chapter 8: quaternions (being written)."""
__all__: list = []
