# Measured natural frequencies of the paper's crankshaft, free-free impact test
# (Table 1, "Experiment" column; hammer at one point, accelerometer at 30 points).
# Families: section 5.1 lists the simulated in-plane modes (312.8, 725.5, 1007.1,
# 1615.4 Hz = Table 1 modes 1, 3, 5, 8) and out-plane modes (364.3, 824.4, 1133.5,
# 1362.7, 1814.1, 1981.3 Hz = modes 2, 4, 6, 7, 9, 10); the experiment column of the
# same mode number carries that family.  The paper gives no mode shapes or damping.
# Note: this is the paper's crankshaft, not cases/i4_reference.yaml (a different I4).
source: "paper Table 1 (experiment), families from section 5.1"
modes:
  - {mode: 1, frequency: 335 Hz, family: in-plane}
  - {mode: 2, frequency: 460 Hz, family: out-plane}
  - {mode: 3, frequency: 750 Hz, family: in-plane}
  - {mode: 4, frequency: 805 Hz, family: out-plane}
  - {mode: 5, frequency: 1080 Hz, family: in-plane}
  - {mode: 6, frequency: 1215 Hz, family: out-plane}
  - {mode: 7, frequency: 1415 Hz, family: out-plane}
  - {mode: 8, frequency: 1610 Hz, family: in-plane}
  - {mode: 9, frequency: 1865 Hz, family: out-plane}
  - {mode: 10, frequency: 1970 Hz, family: out-plane}
