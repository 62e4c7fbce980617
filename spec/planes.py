"""Chapter 3 of the seed: lines and planes (filled in by its own change)."""
