<PHONEME time="0" rhubarb="duplicate-key.json"/>
