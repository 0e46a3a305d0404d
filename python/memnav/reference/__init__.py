"""Slow, obvious implementations used to check the C++ core and as benchmark references."""
