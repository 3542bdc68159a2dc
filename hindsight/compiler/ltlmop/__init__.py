"""LTLMoP projects read as they are: .spec and .regions files, decomposition and import."""
