"""The seed paper: its claims and their reproduction."""
