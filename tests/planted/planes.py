"""Planted bugs of chapter 3 (lines and planes)."""
PLANTED: list = []
