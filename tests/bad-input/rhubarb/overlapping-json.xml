<PHONEME time="0" rhubarb="overlapping.json"/>
