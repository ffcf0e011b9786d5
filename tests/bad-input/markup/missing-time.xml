<MOVEMENT channel="emotion" duration="1" zygomatic_major="0.5"/>
