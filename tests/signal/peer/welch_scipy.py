# The peer values of welch_peer_test.cc: scipy.signal.welch on the signal the
# test builds (scipy 1.10.1, Debian python3-scipy). Run: python3 welch_scipy.py
import numpy as np
from scipy import signal
fs=200.0; n=2000
t=np.arange(n)
x=np.sin(2*np.pi*3.1*t/fs)+0.5*np.cos(2*np.pi*17.3*t/fs+0.3)+0.1*((t*7919)%101)/101.0+0.02*t/n
for det in ['constant','linear']:
    f,p=signal.welch(x,fs=fs,window='hann',nperseg=256,noverlap=128,detrend=det,scaling='density',return_onesided=True)
    idx=[0,1,2,3,4,5,8,16,22,40,64,89,100,127,128]
    print(det, len(f))
    for i in idx: print('    {%d, %.17g},'%(i,p[i]))
