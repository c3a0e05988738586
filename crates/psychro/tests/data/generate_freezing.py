"""Wet-bulb temperatures near 0 C from PsychroLib 2.5 (pip install psychrolib),
the oracle of granflow-psychro's ice/water branch switch:
python3 generate_freezing.py > psychro_freezing.csv"""
import psychrolib as p

p.SetUnitSystem(p.SI)
print("T_C,W,P_Pa,Twb_psy")
for t in [-3.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 10.0]:
    wsat = p.GetSatHumRatio(t, 101325.0)
    for frac in [0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95]:
        w = frac * wsat
        print(f"{t},{w:.8g},101325,{p.GetTWetBulbFromHumRatio(t, w, 101325.0):.10g}")
# The case found from outside: 5 C, W = 0.001855 kg/kg.
print(f"5.0,0.001855,101325,{p.GetTWetBulbFromHumRatio(5.0, 0.001855, 101325.0):.10g}")
