name: larsson_drugge_table1_fe
description: >
  The paper's WBL88/X2-like pantograph of larsson_drugge_table1 (head, strips, suspensions,
  frame unchanged, including the values calibrated there against Table 3 on the lumped line)
  on the finite-element simple catenary of the EN 50318:2002 reference set (60 m spans,
  cited in en50318_2002_reference.yaml). Nothing here is fitted to Table 3: the blind test
  of the paper's conclusions on a catenary a standard can check.
parameters:
  head_suspension: {from: larsson_drugge_table1}
  frame: {from: larsson_drugge_table1}
  head: {from: larsson_drugge_table1}
  catenary: {from: en50318_2002_reference}
