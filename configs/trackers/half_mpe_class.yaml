# What-if tracker class: half the maximum permissible errors of the Leica
# AT500 class (leica_at500.yaml), i.e. transverse 7.5 um + 3 um/m and
# distance 5 um + 0.15 um/m (MPE), sigma = MPE / 2 as for the AT500.
# Not a product: it bounds what buying a markedly better instrument (or
# averaging away the random part of the AT500's error) could gain. The base
# figures are the AT500's: transverse 15 um + 6 um/m, ADM 10 um + 0.3 um/m
# (Leica Absolute Tracker AT500 user manual, MPE per ISO 10360-10:2021).
name: half-MPE tracker class (what-if, half the Leica AT500 MPE)
source: "what-if: Leica Absolute Tracker AT500 user manual MPE (ISO 10360-10:2021) halved"
noise:
  given_as: mpe
  sigma_per_mpe: 0.5
  range: {constant_um: 5, per_m_um: 0.15}
  transverse: {constant_um: 7.5, per_m_um: 3}
