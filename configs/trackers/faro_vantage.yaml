# FARO Vantage class laser tracker (Vantage S6 / E6), from the MPE figures
# of FARO's Vantage data sheet, stated per ASME B89.4.19-2006:
#   angular accuracy 20 um + 5 um/m (transverse);
#   ADM distance accuracy 16 um + 0.8 um/m.
# sigma = MPE / 2, as for the other classes. Figures as FARO publishes them
# (FARO Vantage laser tracker tech sheet); they could not be re-read from a
# retrievable copy while writing this file: check them against the data
# sheet of the unit in the cell.
name: FARO Vantage class (ASME B89.4.19 MPE)
source: "FARO Vantage S6/E6 tech sheet (angular 20 um + 5 um/m, ADM 16 um + 0.8 um/m, MPE per ASME B89.4.19-2006)"
standard: ASME B89.4.19-2006
noise:
  given_as: mpe
  sigma_per_mpe: 0.5
  range: {constant_um: 16, per_m_um: 0.8}
  transverse: {constant_um: 20, per_m_um: 5}
