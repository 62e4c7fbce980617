"""Crosscheck: the command line, the runner over targets, error reports. Adapters for other
libraries (OpenCV, kornia, scipy, ...) arrive with the crosscheck issue."""
