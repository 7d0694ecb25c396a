"""Examples that the docs quote and the tests run."""
