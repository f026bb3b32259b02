"""Views of results: figures and the Markdown report written by ``tractionosc reproduce``."""
