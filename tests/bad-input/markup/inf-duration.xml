<MOVEMENT channel="emotion" time="0" duration="inf" masseter="0.5"/>
