// Contact-law parameters of a scene (docs/physics.md, section 1, paper Table 1).
#pragma once

namespace gransweep {

struct ContactParams {
  double kn = 12000.0;   // normal loading stiffness K_n (N/m)
  double ks = 2400.0;    // tangential stiffness K_s (N/m)
  double kr = 1.0e-2;    // rolling stiffness K_r (N m/rad)
  double ktw = 1.0e-2;   // twisting stiffness K_tw (N m/rad)
  double er = 2.0;       // unload/reload stiffening E_r >= 1 (K_u = E_r K_n)
  double mu_p = 0.4;     // Coulomb sliding friction
  double mu_r = 0.4;     // rolling friction: |M_r| <= mu_r R* f_n
  double mu_tw = 0.4;    // twisting friction: |M_tw| <= mu_tw R* f_n
  double damping = 0.1;  // viscous damping ratio beta, acting only off the virgin branch

  double ku() const { return er * kn; }
  // A mode "acts" when its spring can hold a load; an idle mode is compiled out.
  bool tangential_acts() const { return ks > 0 && mu_p > 0; }
  bool rolling_acts() const { return kr > 0 && mu_r > 0; }
  bool twisting_acts() const { return ktw > 0 && mu_tw > 0; }
  bool damping_acts() const { return damping > 0; }
};

}  // namespace gransweep
