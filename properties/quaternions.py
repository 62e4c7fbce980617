"""Laws of chapter 8: quaternions (being written)."""
