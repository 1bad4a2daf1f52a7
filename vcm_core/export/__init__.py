"""Exporters the core ships: glTF 2.0 (binary and JSON) and a PNG preview."""
