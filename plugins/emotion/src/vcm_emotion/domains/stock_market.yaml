# A domain dictionary for market news and chat about share prices: words that are
# neutral in general English carry emotion when prices move. Layer it with
# `--dictionary stock_market` (a shipped domain) or a path to your own file.
words:
  soar: {category: happy, intensity: 3}
  soars: {category: happy, intensity: 3}
  soared: {category: happy, intensity: 3}
  soaring: {category: happy, intensity: 3}
  surge: {category: happy, intensity: 2}
  surges: {category: happy, intensity: 2}
  surged: {category: happy, intensity: 2}
  rally: {category: happy, intensity: 2}
  rallies: {category: happy, intensity: 2}
  rallied: {category: happy, intensity: 2}
  bullish: {category: happy, intensity: 2}
  gains: {category: happy, intensity: 1}
  gained: {category: happy, intensity: 1}
  rebound: {category: happy, intensity: 1}
  rebounded: {category: happy, intensity: 1}
  outperform: {category: happy, intensity: 1}
  upgrade: {category: happy, intensity: 1}
  upgraded: {category: happy, intensity: 1}
  record high: {category: happy, intensity: 3}
  all-time high: {category: happy, intensity: 3}
  to the moon: {category: happy, intensity: 3}
  plunge: {category: fear, intensity: 3}
  plunges: {category: fear, intensity: 3}
  plunged: {category: fear, intensity: 3}
  crash: {category: fear, intensity: 3}
  crashed: {category: fear, intensity: 3}
  sell-off: {category: fear, intensity: 2}
  selloff: {category: fear, intensity: 2}
  panic selling: {category: fear, intensity: 3}
  bearish: {category: fear, intensity: 2}
  volatile: {category: fear, intensity: 1}
  volatility: {category: fear, intensity: 1}
  recession: {category: fear, intensity: 2}
  default: {category: fear, intensity: 2}
  bankrupt: {category: sad, intensity: 3}
  bankruptcy: {category: sad, intensity: 3}
  tumble: {category: sad, intensity: 2}
  tumbled: {category: sad, intensity: 2}
  slump: {category: sad, intensity: 2}
  slumped: {category: sad, intensity: 2}
  losses: {category: sad, intensity: 2}
  downgrade: {category: sad, intensity: 1}
  downgraded: {category: sad, intensity: 1}
  underperform: {category: sad, intensity: 1}
  fraud: {category: anger, intensity: 3}
  rigged: {category: anger, intensity: 3}
  short squeeze: {category: surprise, intensity: 2}
  unexpectedly: {category: surprise, intensity: 2}
  # In market talk "bull" and "bear" name the market, not the animal's emotion.
  bear: none
  bull: none
