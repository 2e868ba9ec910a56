# Layer 'sensing': see README, "Layout".
