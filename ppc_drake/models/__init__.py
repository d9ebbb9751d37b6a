"""The model in plain numpy: corridor, law, networks, plant matrices, actuators, sensing, truss,
paths and clearance. Nothing here imports pydrake (tests/test_layers.py checks it)."""
