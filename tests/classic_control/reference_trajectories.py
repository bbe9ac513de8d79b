# Reference trajectories for tests/classic: Gymnasium's CartPole-v1 and Acrobot-v1 step()
# equations transcribed in plain Python (float64). Run: python3 tests/classic_control/reference_trajectories.py
import math
from math import cos, sin, pi
def cartpole(s, action):
    gravity=9.8; masscart=1.0; masspole=0.1; total_mass=masspole+masscart; length=0.5
    polemass_length=masspole*length; force_mag=10.0; tau=0.02
    x, x_dot, theta, theta_dot = s
    force = force_mag if action == 1 else -force_mag
    costheta = math.cos(theta); sintheta = math.sin(theta)
    temp = (force + polemass_length * theta_dot**2 * sintheta) / total_mass
    thetaacc = (gravity * sintheta - costheta * temp) / (length * (4.0 / 3.0 - masspole * costheta**2 / total_mass))
    xacc = temp - polemass_length * thetaacc * costheta / total_mass
    x = x + tau * x_dot; x_dot = x_dot + tau * xacc; theta = theta + tau * theta_dot; theta_dot = theta_dot + tau * thetaacc
    return (x, x_dot, theta, theta_dot)
def dsdt(s, a):
    m1=1.0;m2=1.0;l1=1.0;lc1=0.5;lc2=0.5;I1=1.0;I2=1.0;g=9.8
    theta1,theta2,dtheta1,dtheta2=s
    d1 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * cos(theta2)) + I1 + I2
    d2 = m2 * (lc2**2 + l1 * lc2 * cos(theta2)) + I2
    phi2 = m2 * lc2 * g * cos(theta1 + theta2 - pi / 2.0)
    phi1 = (-m2 * l1 * lc2 * dtheta2**2 * sin(theta2) - 2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * sin(theta2)
            + (m1 * lc1 + m2 * l1) * g * cos(theta1 - pi / 2) + phi2)
    ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * dtheta1**2 * sin(theta2) - phi2) / (m2 * lc2**2 + I2 - d2**2 / d1)
    ddtheta1 = -(d2 * ddtheta2 + phi1) / d1
    return [dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0]
def wrap(x,m,M):
    diff=M-m
    while x>M: x=x-diff
    while x<m: x=x+diff
    return x
def acrobot(s, action):
    torque=[-1.0,0.0,1.0][action]
    y0=list(s)+[torque]; dt=0.2; dt2=dt/2.0
    k1=dsdt(y0[:4],torque)
    k2=dsdt([y0[i]+dt2*k1[i] for i in range(4)],torque)
    k3=dsdt([y0[i]+dt2*k2[i] for i in range(4)],torque)
    k4=dsdt([y0[i]+dt*k3[i] for i in range(4)],torque)
    ns=[y0[i]+dt/6.0*(k1[i]+2*k2[i]+2*k3[i]+k4[i]) for i in range(4)]
    ns[0]=wrap(ns[0],-pi,pi); ns[1]=wrap(ns[1],-pi,pi)
    ns[2]=min(max(ns[2],-4*pi),4*pi); ns[3]=min(max(ns[3],-9*pi),9*pi)
    return ns
print("cartpole from 0, action 1:", repr(cartpole((0,0,0,0),1)))
s=(0.01,-0.02,0.03,-0.04)
for t in range(1,31):
    s=cartpole(s, (t//3)%2)
    if t in (10,20,30): print("cartpole t=%d"%t, ", ".join(repr(v) for v in s))
s=[0.05,-0.03,0.02,0.01]
for t in range(1,41):
    s=acrobot(s, t%3)
    if t in (1,20,40): print("acrobot t=%d"%t, ", ".join(repr(v) for v in s), -cos(s[0])-cos(s[1]+s[0]))
# bang-bang energy pumping until the goal, to have a terminating reference
s=[0.0,0.0,0.0,0.0]; t=0
while True:
    a = 2 if s[2] >= 0 else 0
    s=acrobot(s,a); t+=1
    if -cos(s[0])-cos(s[1]+s[0])>1.0 or t>=500: break
print("acrobot pump: steps", t, ", ".join(repr(v) for v in s))
s=(0.01,-0.02,0.03,-0.04)
for t in range(1,31):
    s=cartpole(s, (t//3)%2)
    if abs(s[2])>12*2*math.pi/360 or abs(s[0])>2.4: print("cartpole terminates at t", t, repr(s)); break
for name,ctl in [("d2",lambda s: 2 if s[3]>=0 else 0),("-d2",lambda s: 0 if s[3]>=0 else 2),("-d1",lambda s: 0 if s[2]>=0 else 2)]:
    s=[0.0,0.0,0.0,0.0]; t=0
    while True:
        s=acrobot(s,ctl(s)); t+=1
        if -cos(s[0])-cos(s[1]+s[0])>1.0 or t>=500: break
    print("acrobot pump", name, "steps", t, ", ".join(repr(v) for v in s))
print("clip check", acrobot([3.0,-3.0,100.0,-100.0],1))
