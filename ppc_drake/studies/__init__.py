"""Studies made of many runs: campaigns, the gain search, the towing study, the design-choice
studies, the claims report with its verdicts, the README's generated blocks and the bench."""
