# Layer 'task': see README, "Layout".
