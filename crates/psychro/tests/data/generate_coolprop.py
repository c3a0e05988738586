#!/usr/bin/env python3
"""Reference property tables from CoolProp 8.0.0 (pip install CoolProp==8.0.0).

Not run by CI: the tables it writes are committed next to it. Air: Lemmon et
al. (2000) pseudo-pure air at 101325 Pa; water: IAPWS-95 (liquid and
saturation), vapour as a dilute gas (5 % of the saturation pressure, at most
1000 Pa); transport: IAPWS 2008 viscosity / 2011 conductivity and Lemmon &
Jacobsen (2004) for air.
"""
import CoolProp
import CoolProp.CoolProp as CP

assert CoolProp.__version__.startswith("8.0"), CoolProp.__version__

with open("coolprop_air.csv", "w") as f:
    f.write("T_K,cp_J_kgK,mu_Pa_s,k_W_mK\n")
    for t in range(250, 451, 10):
        T = float(t)
        f.write("%g,%.10g,%.10g,%.10g\n" % (T, CP.PropsSI("C", "T", T, "P", 101325.0, "Air"),
                                            CP.PropsSI("V", "T", T, "P", 101325.0, "Air"),
                                            CP.PropsSI("L", "T", T, "P", 101325.0, "Air")))

with open("coolprop_vapour.csv", "w") as f:
    f.write("T_K,p_Pa,cp_J_kgK,mu_Pa_s,k_W_mK\n")
    for t in range(275, 451, 10):
        T = float(t)
        p = min(0.05 * CP.PropsSI("P", "T", T, "Q", 1, "Water"), 1000.0)
        f.write("%g,%.6g,%.10g,%.10g,%.10g\n" % (T, p, CP.PropsSI("C", "T", T, "P", p, "Water"),
                                                 CP.PropsSI("V", "T", T, "P", p, "Water"),
                                                 CP.PropsSI("L", "T", T, "P", p, "Water")))

with open("coolprop_liquid.csv", "w") as f:
    f.write("T_K,rho_kg_m3,cp_J_kgK,h_fg_J_kg,p_sat_Pa\n")
    for i in range(0, 20):
        T = 275.15 + 5.0 * i
        hl = CP.PropsSI("H", "T", T, "Q", 0, "Water")
        hv = CP.PropsSI("H", "T", T, "Q", 1, "Water")
        f.write("%.2f,%.10g,%.10g,%.10g,%.10g\n" % (T, CP.PropsSI("D", "T", T, "Q", 0, "Water"),
                                                  CP.PropsSI("C", "T", T, "Q", 0, "Water"), hv - hl,
                                                  CP.PropsSI("P", "T", T, "Q", 0, "Water")))

# Dry air at 298.15 K, 1 atm: the reference properties of `lumped-heating`.
with open("lumped_air_298K.csv", "w") as f:
    T, p = 298.15, 101325.0
    f.write("T_K,p_Pa,rho_kg_m3,mu_Pa_s,k_W_mK,cp_J_kgK\n")
    f.write("%g,%g,%.10g,%.10g,%.10g,%.10g\n" % (T, p, CP.PropsSI("D", "T", T, "P", p, "Air"),
                                               CP.PropsSI("V", "T", T, "P", p, "Air"),
                                               CP.PropsSI("L", "T", T, "P", p, "Air"),
                                               CP.PropsSI("C", "T", T, "P", p, "Air")))
