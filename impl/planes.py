"""Chapter 3: lines and planes (filled in by its own change)."""
__all__: list = []
