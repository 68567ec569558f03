"""The `hipex` command line."""
