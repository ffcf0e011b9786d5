<CONFIG tick_hz="50"/>
<BLINK time="0.5"/>
<CONFIG seed="7"/>
