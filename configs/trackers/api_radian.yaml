# API (Automated Precision Inc.) Radian class laser tracker, from the MPE
# figures of API's Radian data sheet, stated per ASME B89.4.19:
#   3D (angular, transverse) 10 um + 5 um/m;
#   ADM distance 10 um + 0.5 um/m (API quotes the IFM at 0.5 um/m too).
# sigma = MPE / 2, as for the Leica classes (B89.4.19 MPEs are likewise
# bounds on test errors, not standard deviations). Figures as API publishes
# them for the Radian (Radian Core/Pro brochure); they could not be re-read
# from a retrievable copy while writing this file: check them against the
# data sheet of the unit in the cell.
name: API Radian class (ASME B89.4.19 MPE)
source: "API Radian data sheet (3D 10 um + 5 um/m, ADM 10 um + 0.5 um/m, MPE per ASME B89.4.19)"
standard: ASME B89.4.19
noise:
  given_as: mpe
  sigma_per_mpe: 0.5
  range: {constant_um: 10, per_m_um: 0.5}
  transverse: {constant_um: 10, per_m_um: 5}
