"""Chapter 8 of the seed: quaternions (being written)."""
