// Canary for engine.m4_float_check_*: single-precision arithmetic, which the
// M4's FPU does in VFP instructions, and double, which it calls soft-float
// helpers for (__aeabi_ddiv). The float check must report both.
float canary_scale(float a, float b) { return a * b + 0.5f; }
double canary_ratio(double a, double b) { return a / b; }
