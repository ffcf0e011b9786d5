<MOVEMENT channel="emotion" time="0" duration="1" masseter="-0.5"/>
