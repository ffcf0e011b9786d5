<PHONEME time="0" rhubarb="backwards.tsv"/>
