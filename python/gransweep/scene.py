"""Values of a scene (or a summary) by JSON pointer, as sweep specs name them."""

_MISSING = object()


def pointer_get(doc, pointer, default=_MISSING):
    """The value at a JSON pointer (RFC 6901) in doc; default when a key is absent, or
    KeyError if no default is given."""
    for part in pointer.lstrip("/").split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(doc, list) and part.isdigit() and int(part) < len(doc):
            doc = doc[int(part)]
            continue
        if not isinstance(doc, dict) or part not in doc:
            if default is _MISSING:
                raise KeyError(pointer)
            return default
        doc = doc[part]
    return doc
