# Layer 'control': see README, "Layout".
