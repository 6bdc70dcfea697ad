"""Parameters: the registry of every named parameter, the validating dataclasses, parameter files and presets."""
