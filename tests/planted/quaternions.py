"""Planted bugs of chapter 8 (being written)."""
PLANTED: list = []
