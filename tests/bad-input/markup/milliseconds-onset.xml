<MOVEMENT channel="emotion" time="0" duration="2" onset="300" offset="0.3" zygomatic_major="0.5"/>
