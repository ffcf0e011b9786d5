<CONFIG tick_hz="50" seed="7" threshold="0.02" priority="emotion,speech"
        dmin_offset="0.2" dmin_onset.zygomatic_major="0.4"
        random_blinks="off" idle_motion="on" auto_signals="on"/>
<PHONEME time="0.2" phones="h:80 @:60 l:70 oU:250 _:100"/>
<PHONEME time="2" phones="a:150 u::150 aI:200 'E:90"/>
<MOVEMENT channel="emotion" time="0.2" duration="1.5" onset="0.4" offset="0.5"
          zygomatic_major="0.7" orbicularis_oculi_orbitalis_l="0.3"/>
<EMOTIONDISPLAY time="1" duration="3.0" onset="0.5" happiness="1" sadness="0.2"/>
<BLINK time="1.5" duration="0.45"/>
<CONVSIGNAL time="0.2" duration="0.8" type="brow_raise" intensity="0.6"/>
<GAZE time="0" duration="1.5" yaw="0.4" pitch="-0.2" onset="0.1" offset="0.2"/>
<HEAD time="0" duration="1.5" pitch="0.1" yaw="0.25" roll="-0.05"/>
<HEAD type="shake" time="3" duration="1.2" repeat="2" intensity="0.5"/>
