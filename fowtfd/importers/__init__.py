"""Importers of other tools' model files into a fowtfd configuration (``fowtfd import ...``)."""
