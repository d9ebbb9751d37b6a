"""Markdown tables, the one writer the report, its studies and the README share."""


def table_lines(header, rows):
    """A Markdown table as lines; a pipe inside a cell would end it, so it is escaped."""

    def row(cells):
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return [row(header), "|" + "---|" * len(header)] + [row(r) for r in rows]


def table(header, rows):
    """A Markdown table as one text."""
    return "\n".join(table_lines(header, rows))
