"""OpenMDAO drivers of the co-design outer loop."""
