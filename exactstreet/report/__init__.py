"""The HTML report and the SVG drawing it uses."""
