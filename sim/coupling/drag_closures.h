// Dimensionless drag F(Re, eps) of eq. 2.11, F_d = 6 pi mu_g R_p (u - v) F: Ergun/Wen-Yu
// (eq. 2.12) and van der Hoef-Beetstra (eq. 2.13). Re = 2 R_p rho_g eps |u - v| / mu_g.
#pragma once
#include "sim/gas/gas_model.h"

namespace vibrobed::sim {

double ergunWenYu(double reynolds, double voidFraction);  // eq. 2.12
double beetstra(double reynolds, double voidFraction);    // eq. 2.13
double dragFactor(DragClosure closure, double reynolds, double voidFraction);

}  // namespace vibrobed::sim
