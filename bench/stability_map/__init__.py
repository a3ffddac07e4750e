"""bench/stability-map's axes, one module each (the entry point is
bench/stability-map)."""
