"""The HTML page around every report (sweep, sweep comparison, 2D and 3D
validation): one head, one table style, the body parts in order."""
import html

STYLE = ("body{font-family:sans-serif;max-width:80em;margin:1em auto}table{border-collapse:collapse;margin:0.5em 0}"
         "td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}.warn{color:#a00}figure{margin:1em 0}")


def page(title, parts, style=""):
    """The whole document: TITLE (plain text), PARTS (HTML strings), extra CSS."""
    return ("<!doctype html><html><head><meta charset=utf-8><title>" + html.escape(title) + "</title><style>"
            + STYLE + style + "</style></head><body>\n" + "\n".join(parts) + "\n</body></html>\n")


def write_page(path, title, parts, style=""):
    with open(path, "w") as f:
        f.write(page(title, parts, style))
