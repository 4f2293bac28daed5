"""Streets: the street decision, its reference, input formats, bundled examples and
builders of street families."""
