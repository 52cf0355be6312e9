"""What a run is: the classification rules, settled labels, the classification of one point."""
