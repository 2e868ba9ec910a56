# Layer 'sim': see README, "Layout".
