# Leica Absolute Tracker AT960 class (the AT960-MR/LR of the Leica
# Absolute Tracker family), from the maximum permissible errors of Leica's
# AT960 data sheet, stated per ISO 10360-10:2016:
#   transverse (angular) U_xyz 15 um + 6 um/m;
#   distance, absolute interferometer (AIFM) 0.5 um/m; the data sheet gives
#   no constant term for it, and the AT500's ADM R0 term is not claimed here.
# Typical errors are about half the MPE (Leica's own statement for its
# absolute trackers), hence sigma = MPE / 2. Figures from the data sheet as
# Leica publishes it (Leica Absolute Tracker AT960 product brochure); they
# could not be re-read from a retrievable copy while writing this file, so
# check them against the data sheet of the unit in the cell.
name: Leica AT960 class (ISO 10360-10 MPE)
source: "Leica Absolute Tracker AT960 data sheet (U_xyz 15 um + 6 um/m, AIFM 0.5 um/m, MPE per ISO 10360-10:2016)"
standard: ISO 10360-10:2016
noise:
  given_as: mpe
  sigma_per_mpe: 0.5
  range: {constant_um: 0, per_m_um: 0.5}
  transverse: {constant_um: 15, per_m_um: 6}
