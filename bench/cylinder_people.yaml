# People as rigid cylinders, a perception that looks for single arcs and takes a mask's
# every point as its person's, and MPC-CBF's IPOPT cut at 0.1 s of CPU time (which makes
# its runs depend on how busy the machine is): the configuration of the tables that
# docs/ mark "cylinder people". memnav bench --config bench/cylinder_people.yaml ...
sim:
  person_legs: false
perception:
  leg_gap_max: 0.0
  mask_depth: 100.0
mpc_cbf:
  ipopt_max_iter: 2000
  ipopt_max_cpu_time: 0.1
