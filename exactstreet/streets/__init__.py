"""Streets: the street decision and its independent second method, input formats, bundled
examples and builders of street families."""
