name: larsson_drugge_table1_fe_modal
description: >
  larsson_drugge_table1_fe on the reduced FE line: the same pantograph and the same EN 50318
  reference catenary values, the line reduced to its modes (model fe_modal,
  docs/fe_modal.md). Nothing here is fitted to Table 3.
parameters:
  head_suspension: {from: larsson_drugge_table1}
  frame: {from: larsson_drugge_table1}
  head: {from: larsson_drugge_table1}
  catenary: {from: en50318_2002_reference, model: fe_modal}
