# Leica Absolute Tracker AT500 class, from its maximum permissible errors
# (ISO 10360-10:2021, Annex D, laser tracker subsystem): transverse
# e_T 15 um + 6 um/m, distance (ADM) e_ADM 10 um + 0.3 um/m; R0 5 um.
# The manual says typical results are half the MPE, hence sigma = MPE / 2.
# Source: Leica AT500 User Manual, 2.8 "Accuracy" (page 39), as reproduced at
#   https://www.manualslib.com/manual/2861259/Leica-At500.html?page=39
name: Leica AT500 class (ISO 10360-10 MPE)
source: "Leica Absolute Tracker AT500 user manual, accuracy specifications (MPE per ISO 10360-10)"
standard: ISO 10360-10:2021
noise:
  given_as: mpe
  sigma_per_mpe: 0.5
  range: {constant_um: 10, per_m_um: 0.3}
  transverse: {constant_um: 15, per_m_um: 6}
