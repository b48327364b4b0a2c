"""The browser twins' tests, a package so that their names may match the Python tests' (``tests/js/test_exact.py`` beside ``tests/test_exact.py``)."""
