"""json_get.py FILE POINTER: print the value at an RFC 6901 pointer of FILE.

Strings print bare, other values as compact JSON; a missing value prints
<missing>. Used by the integration tests (jq is not a dependency)."""
import json
import sys


def walk(doc, pointer):
    if pointer == "":
        return doc
    for token in pointer.split("/")[1:]:
        token = token.replace("~1", "/").replace("~0", "~")
        if isinstance(doc, list):
            if not token.isdigit() or int(token) >= len(doc):
                raise KeyError(token)
            doc = doc[int(token)]
        elif isinstance(doc, dict):
            doc = doc[token]
        else:
            raise KeyError(token)
    return doc


def main():
    with open(sys.argv[1], "rb") as f:
        doc = json.load(f)
    try:
        value = walk(doc, sys.argv[2])
    except KeyError:
        print("<missing>")
        return
    print(value if isinstance(value, str) else json.dumps(value, separators=(",", ":")))


main()
