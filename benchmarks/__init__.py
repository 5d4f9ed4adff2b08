"""Side-by-side timings of kfanim against reference libraries (``python -m benchmarks``)."""
