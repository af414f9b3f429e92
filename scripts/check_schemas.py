#!/usr/bin/env python3
"""Validates Interlock's JSON documents against the JSON Schemas in docs/schema (Draft 2020-12).

    python3 -m pip install jsonschema     # the one dependency
    python3 scripts/check_schemas.py SCHEMA_DIR DOCUMENT_DIR

Every file in DOCUMENT_DIR is named `<anything>--<schema file name>` (for example
`007--analyze.schema.json`) and holds one document, validated against SCHEMA_DIR/<schema file name>.
Each schema used must also refuse a bare number, so that a schema that takes anything cannot pass.
Prints one line per problem and exits 1 if there is any, 0 otherwise (2 for bad arguments, 3
when jsonschema is not installed).

The `schema` test of the CLI writes the documents the binary, the viewer and the studio really
produce and runs this script: the validator is python-jsonschema, written apart from the Rust code
that generates the schemas (schemars) and writes the documents (serde).
"""
import json
import sys
from pathlib import Path


def main(argv):
    try:
        import jsonschema
    except ImportError:
        print("check_schemas.py needs jsonschema: python3 -m pip install jsonschema", file=sys.stderr)
        return 3
    if len(argv) != 3:
        print("usage: python3 scripts/check_schemas.py SCHEMA_DIR DOCUMENT_DIR", file=sys.stderr)
        return 2
    schemas, documents = Path(argv[1]), Path(argv[2])
    validators = {}
    problems = []
    files = sorted(documents.iterdir())
    for path in files:
        _, sep, name = path.name.partition("--")
        if not sep:
            problems.append(f"{path.name}: not named <anything>--<schema file name>")
            continue
        if name not in validators:
            schema = json.loads((schemas / name).read_text())
            jsonschema.Draft202012Validator.check_schema(schema)
            validators[name] = jsonschema.Draft202012Validator(schema)
            if validators[name].is_valid(12345):
                problems.append(f"{name} takes anything")
        document = json.loads(path.read_text())
        for e in validators[name].iter_errors(document):
            problems.append(f"{path.name}: {e.message} at /{'/'.join(map(str, e.absolute_path))}")
    for p in problems:
        print(p)
    print(f"{len(files)} documents against {len(validators)} schemas: {len(problems)} problems", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
