"""The model: the vehicle, the contact, the scenario and its checks, the compiled system and the metrics."""
