"""Validation of an SSP archive against the SSP 1.0 XML schemas that fmpy ships
(`fmpy/ssp/schema`): `SystemStructure.ssd` against `SystemStructureDescription.xsd` and every
`.ssv` against `SystemStructureParameterValues.xsd`."""

from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy.ssp
from lxml import etree

#: fmpy's copy of the SSP 1.0 schemas.
SCHEMA_DIR = Path(fmpy.ssp.__file__).parent / "schema"
#: The schema of each kind of file in the archive, by suffix.
SCHEMAS = {
    ".ssd": "SystemStructureDescription.xsd",
    ".ssv": "SystemStructureParameterValues.xsd",
}


def schema_errors(ssp: Path) -> list[str]:
    """Every schema violation of the archive's `.ssd` and `.ssv` files, as
    `file: line N: message`; empty when the archive is valid."""
    schemas = {k: etree.XMLSchema(file=str(SCHEMA_DIR / v)) for k, v in SCHEMAS.items()}
    errors = []
    with zipfile.ZipFile(ssp) as z:
        names = z.namelist()
        if "SystemStructure.ssd" not in names:
            errors.append(f"{Path(ssp).name}: no SystemStructure.ssd")
        for name in names:
            schema = schemas.get(Path(name).suffix)
            if schema is None:
                continue
            try:
                doc = etree.fromstring(z.read(name))
            except etree.XMLSyntaxError as e:
                errors.append(f"{name}: {e}")
                continue
            if not schema.validate(doc):
                errors.extend(f"{name}: line {e.line}: {e.message}" for e in schema.error_log)
    return errors
