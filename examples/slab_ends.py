"""The ends of a floating slab: a train runs from direct fixation onto an 80 m slab and
off it again (the ``fst-ends`` preset), with softer bearings than the paper's on the slab.

Prints what happens at each transition: the rail deflection near it against away from
it, the step and the gradient a wheel meets, how far the free slab end goes down and the
bearing force per metre there. The figure shows the responses at the sensors and the
envelopes along the route, the slab shaded.
"""

import slabtrack

cfg = slabtrack.load_config(preset="fst-ends").with_updates(
    {"track.sections[1].bearings.stiffness": "25 MN/m^2"}  # the slab's stretch only
)
result = slabtrack.simulate(cfg)
for row in result.transitions():
    print(f"x = {row['x']:g} m, {row['before']} -> {row['after']}: rail deflection "
          f"{row['rail_deflection_near'] * 1e3:.3f} mm near, step "
          f"{row['rail_deflection_step'] * 1e3:+.3f} mm, gradient "
          f"{row['rail_deflection_gradient'] * 1e3:.3f} mm/m; slab end "
          f"{row['slab_end_deflection'] * 1e3:.3f} mm, bearings "
          f"{row['slab_end_bearing_force'] * 1e-3:.1f} kN/m")
worst = result.metrics()["slab_end_deflection"]
print(f"largest slab end deflection = {worst * 1e3:.3f} mm")
result.plot("slab_ends.png")
