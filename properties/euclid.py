"""Laws of chapter 2 (next)."""
