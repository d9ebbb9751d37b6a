"""The Drake systems of the closed loop, one per file, each a thin shell around models/.

Every system's docstring has the same block: Ports (with units), State, Assumptions and
limitations. Composite systems are Diagram subclasses built with DiagramBuilder.BuildInto.
"""
