# Layer 'io': see README, "Layout".
