# Thesis outdoor test with the N = 7 of Table 4.3 (the text of 4.5.2 says 8).
name: outdoor_7
mode: outdoor
agents:
  count: 7
