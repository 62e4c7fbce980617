"""The conformance vectors: one JSON file per spec ID and schema.json, package data (written by
`cgconform vectors export`, read through importlib.resources). No code lives here."""
