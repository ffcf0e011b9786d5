<MOVEMENT channel="emotion" time="1.5" duration="20000" zygomatic_major="0.5"/>
