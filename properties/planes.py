"""Laws of chapter 3 (filled in by its own change)."""
