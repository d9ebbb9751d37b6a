"""A plug-in module that fails on import."""

raise ImportError("needs a package that is not installed")
