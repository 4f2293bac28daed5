"""Certificates: build, write and load the certificate of a street's verdicts
(schema in ``schemas/``)."""
